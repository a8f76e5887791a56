"""The lumped-parameter network (Tables 5-8): nodes, connections and one builder per connection
family."""

from gearmodel._exports import lazy_exports

#: public names of the sub-modules, imported on first use (no import cycles)
_EXPORTS = {
    "LeakageSettings": "settings",
    "Network": "network",
    "PortSettings": "settings",
    "build_network": "builder",
    "cchgp_openings": "openings",
    "groove_connections": "openings",
    "involute_openings": "openings",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
