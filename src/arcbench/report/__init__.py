"""Reports: CSV and LaTeX table writers, table rows, the paper figures and their examples."""
