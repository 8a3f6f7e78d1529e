import os
import sys

# The package lives in python/sweep_data: make it importable without installing it.
sys.path.insert(0, os.path.abspath(os.path.join(os.path.dirname(__file__), os.pardir)))
