"""Running ffmpeg: the binary, its encoders, processes fed through pipes, failures in words."""
