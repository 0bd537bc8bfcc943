// Box2D backend tests: issue 3 (placeholder, no tests yet).
