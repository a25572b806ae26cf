"""The file edge: model files (TOML) read and written, the SI helicopter builder, the built-in examples."""
