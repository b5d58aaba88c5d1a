"""Containers: coded frames copied into MP4, MOV and MKV and timed by one rule (mux), the
Matroska stream that carries them to ffmpeg (ebml), QuickTime atoms (quicktime)."""
