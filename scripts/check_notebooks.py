"""The notebooks of docs/notebooks run as written, and are kept without outputs.

Each is executed by nbclient on the venv's own kernel in a folder of its own (they write their
files beside them), with EDRILL_BIN (the first argument) for the one that logs a job with the
command line. A cell that raises fails the check; so does a stored output or execution count.
"""
import os
import pathlib
import shutil
import sys
import tempfile

import nbformat
from nbclient import NotebookClient

root = pathlib.Path(__file__).resolve().parent.parent
# Absolute: each notebook runs in a folder of its own.
os.environ["EDRILL_BIN"] = os.path.abspath(sys.argv[1])
os.environ.setdefault("MPLBACKEND", "Agg")
notebooks = sorted((root / "docs" / "notebooks").glob("*.ipynb"))
assert len(notebooks) >= 3, notebooks
for path in notebooks:
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert not cell.outputs and cell.execution_count is None, (
                f"{path.name}: outputs are kept in the repository (strip them)")
    work = pathlib.Path(tempfile.mkdtemp(prefix="edrill-notebook-"))
    try:
        NotebookClient(nb, timeout=900, kernel_name="python3",
                       resources={"metadata": {"path": str(work)}}).execute()
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"notebooks: {path.name} ran ({len(nb.cells)} cells)")
print(f"notebooks: {len(notebooks)} passed")
