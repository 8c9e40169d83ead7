# hepatica-cli: every algorithm as a batch subcommand.
