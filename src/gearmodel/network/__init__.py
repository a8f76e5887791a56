"""The lumped-parameter network (Tables 5-8): nodes, connections and one builder per connection
family."""

from gearmodel._exports import lazy_exports

#: public names of the sub-modules, imported on first use (no import cycles)
_EXPORTS = {
    "LeakageSettings": "builder",
    "Network": "builder",
    "PortSettings": "builder",
    "build_network": "builder",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
