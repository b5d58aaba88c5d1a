"""One module a command (or a family of commands): its parser and what it runs."""
