"""Images to cells: greys resampled by area and quantised, and the PNG data read with care."""
