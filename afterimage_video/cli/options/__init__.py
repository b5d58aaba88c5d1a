"""The options that several commands share: a render's, its targets', its deliveries'."""
