"""Time: the timeline of segments and frames, frame rates, timecodes, what each image shows."""
