"""The ``fsc`` command line (SPEC section 7): one module per subcommand, loaded on demand."""
