# Header-only constants of every module (units.h); links nothing.
glio_module(glio_common)
