// Placeholder: comparison tests.
