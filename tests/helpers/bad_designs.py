"""Design files that cannot be used at all, each with the line its error names and words the
message holds (None: refused without a line, as XInclude is never followed)."""

HEAD = b'<?xml version="1.0" encoding="UTF-8"?>\n'
ROOT = b'<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0">\n'

BOMB = HEAD + b"""<!DOCTYPE scxml [
  <!ENTITY a "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa">
  <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">
  <!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">
  <!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;">
  <!ENTITY e "&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;">
  <!ENTITY f "&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;">
  <!ENTITY g "&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;">
]>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" name="&g;">
  <state id="A"/>
</scxml>
"""

CASES = {
    "truncated": (HEAD + ROOT + b'  <state id="A" x="1" y="2">\n    <transition id="T', 4,
                  "never closed"),
    "truncated-after-tag": (HEAD + ROOT + b'  <state id="A" x="1" y="2">\n', 4, "malformed XML"),
    "mismatched-tags": (HEAD + ROOT + b'  <state id="A">\n  </action>\n</scxml>\n', 4,
                        "malformed XML"),
    "not-utf8": (HEAD + ROOT + b'  <state id="Caf\xe9"/>\n</scxml>\n', 3, "not UTF-8"),
    "utf16": ('<?xml version="1.0"?><scxml/>'.encode("utf-16"), 1, "not UTF-8"),
    "not-xml": (b"This is a shopping list:\n- milk\n", 1, "not an XML document"),
    "binary": (bytes(range(1, 9)) + b"\x00\x00", 1, "not an XML document"),
    "empty": (b"", 1, "empty"),
    "blank": (b"  \n\n", 1, "empty"),
    "wrong-root": (HEAD + b"<html>\n<body/>\n</html>\n", 2, "root element is <html>"),
    "entity-bomb": (BOMB, 2, "declares entities"),
    "external-entity": (HEAD + b'<!DOCTYPE scxml [<!ENTITY x SYSTEM "file:///etc/passwd">]>\n'
                        b'<scxml name="&x;"/>\n', 2, "declares entities"),
    "parameter-entity": (HEAD + b'<!DOCTYPE scxml [<!ENTITY % p SYSTEM "http://example.com/x">'
                         b'%p;]>\n<scxml/>\n', 2, "declares entities"),
    "external-dtd": (HEAD + b'<!DOCTYPE scxml SYSTEM "http://example.com/scxml.dtd">\n<scxml/>\n',
                     2, "external DTD"),
    "plain-doctype": (HEAD + b"<!DOCTYPE scxml>\n<scxml/>\n", 2, "no DTD"),
    "undefined-entity": (HEAD + ROOT + b'  <state id="&nbsp;"/>\n</scxml>\n', 3,
                         "Entity 'nbsp' not defined"),
    "unclosed-quote": (HEAD + ROOT + b'  <state id="A x="1"/>\n</scxml>\n', 3, "malformed XML"),
    "xinclude": (HEAD + ROOT + b'  <xi:include xmlns:xi="http://www.w3.org/2001/XInclude" '
                 b'href="/etc/passwd" parse="text"/>\n</scxml>\n', None, None),
}
