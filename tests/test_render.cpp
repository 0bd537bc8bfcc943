// Rendering tests: issue 4 (placeholder, no tests yet).
