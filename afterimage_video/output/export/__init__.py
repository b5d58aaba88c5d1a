"""The orchestration: a request for a video, its formats and options, every file written or
none, no output replacing an input.
"""
