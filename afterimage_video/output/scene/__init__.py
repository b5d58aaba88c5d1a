"""The timeline as a glTF 2.0 scene: one unlit, textured quad for each image, one root node,
and an animation that shows each quad while the video would show its image.

See docs/vr-and-3d.md. :mod:`geometry` sizes the quads for the visual angle, :mod:`keys`
lays the timeline out as animation keys, :mod:`document` builds the glTF JSON and its
binary buffer, :mod:`container` writes them as .glb or .gltf, and :mod:`writer` is what
the export calls.
"""
