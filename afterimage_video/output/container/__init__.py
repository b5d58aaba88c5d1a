"""Containers: the Matroska stream that carries coded frames to ffmpeg, QuickTime atoms."""
