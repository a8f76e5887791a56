"""The lumped-parameter network (Tables 5-8): nodes, connections and one builder per connection
family."""

from typing import TYPE_CHECKING

from gearmodel._exports import lazy_exports

if TYPE_CHECKING:  # the face's names, imported on first use (gearmodel._exports)
    from gearmodel.network.builder import build_network
    from gearmodel.network.network import Network
    from gearmodel.network.openings import (
        cchgp_openings,
        groove_connections,
        involute_openings,
    )
    from gearmodel.network.settings import LeakageSettings, PortSettings

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
