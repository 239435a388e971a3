"""The localizability probe: probe models, validation-only selection, the locked evaluation."""
