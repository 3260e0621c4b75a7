"""A sentence-embedding translator for lancar-bench, registered as ``minilm``."""
