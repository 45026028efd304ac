"""Benchmarks (`make bench`): each module of this package has run() -> list[Row]; see __main__."""
