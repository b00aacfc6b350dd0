"""The live link (SPEC section 9): a running controller publishes its step records over TCP
as JSON Lines to any number of viewers; a viewer connects at any time and reconnects after
the controller restarts.

* :mod:`fsc.link.protocol`: the lines on the wire (hello, records, dropped, heartbeat);
* :mod:`fsc.link.publisher`: :class:`Publisher`, the controller's side, which never blocks the
  control loop (a sender thread; a step only appends to one bounded queue per viewer);
* :mod:`fsc.link.viewer`: :func:`follow`, the viewer's side, which reconnects by itself.

Qt-free: the designer and ``fsc monitor`` both build on it.
"""

from fsc.link.protocol import PROTOCOL_VERSION, hello_for
from fsc.link.publisher import Publisher
from fsc.link.viewer import LinkEvent, follow, parse_address

__all__ = ["PROTOCOL_VERSION", "LinkEvent", "Publisher", "follow", "hello_for",
           "parse_address"]
