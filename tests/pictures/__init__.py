"""Pictures (dot, mermaid, svg, png), layout and the export/import commands."""
