// Power-limited mission models (issue 8): being written.
