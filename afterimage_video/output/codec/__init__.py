"""Codec syntax: H.264 and HEVC bitstreams written and rewritten bit for bit, CABAC, the
H.264 levels, and the colour conversions the encoders are given.
"""
