"""Post-processing of wcmps outputs: read case and campaign folders, draw the study's figures, write the report."""

__version__ = "0.1.0"
