"""File formats: the native ``.fsc`` dialect (:mod:`fsc.io.fsc_format`), hardened XML loading
(:mod:`fsc.io.xmlsafe`), atomic writes (:mod:`fsc.io.atomic`), and the other parts' formats
(W3C SCXML, pictures)."""
