"""The Python API: a sequence from keyword arguments or a preset, its images as numpy arrays,
its audit, and every output the command line writes (docs/python.md).

``afterimage_video.sequence(...)`` and :class:`Sequence` are re-exported by the package;
the studio (``afterimage_video.studio``) stands on the same classes.
"""
