"""The bundled graph files, installed as the package data of ``loomgraph.graphs``.

One YAML file per model or variant; ``loomgraph.graphfiles`` finds them by name.
"""
