"""Platform profile tests."""
