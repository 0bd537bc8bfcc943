// Placeholder: analysis measures (issue 4/5) are being written.
