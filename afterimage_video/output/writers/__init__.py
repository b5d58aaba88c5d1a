"""The writers, one module a file kind: MP4, HEVC MP4, MOV and MKV, GIF, PNG sequences,
stills, previews and the manifest.
"""
