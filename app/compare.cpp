// Placeholder: the comparison of Box2D against the reference (issue 4) is being written.
