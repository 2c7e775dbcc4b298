"""The Foxglove view of the stack: a live WebSocket bridge (``python -m foxglove_bridge``)
and an LCM log -> MCAP exporter (``python -m foxglove_bridge.export``), both through
:class:`foxglove_bridge.scene.Translator`. Install with the ``[view]`` extra."""
