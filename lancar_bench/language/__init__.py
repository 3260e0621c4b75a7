"""Language layer: describers (parameters -> sentence) and translators (sentence -> levels)."""
