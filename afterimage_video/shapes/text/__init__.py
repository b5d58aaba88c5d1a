"""Words to cells: the grid font and the user's fonts, shaping, layout and legibility, and
the lettering of cards."""
