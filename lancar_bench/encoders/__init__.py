"""Context encoders (plugins): what the policy sees beside its 16 sensor values."""
