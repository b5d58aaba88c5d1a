"""Codec syntax: an image coded once and repeated bit for bit (still: the interface H.264 and
HEVC both give, and its check), their bitstreams (h264, hevc, nal, cabac), the H.264 levels,
and the colour conversions the encoders are given."""
