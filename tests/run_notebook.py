"""Run one notebook of examples/notebooks/ as CI does: every cell in order in a fresh kernel
(nbclient; Debian python3-nbclient and python3-ipykernel, whose kernel is /usr/bin/python3), in a
temporary folder, failing at the first error; the notebooks check their own results with asserts.
Also fails if the notebook is stored with outputs (they are stored without, so that a diff shows
the code). Usage: run_notebook.py NOTEBOOK.ipynb"""
import os
import sys
import tempfile

import nbformat
from nbclient import NotebookClient


def main(path):
    nb = nbformat.read(path, as_version=4)
    for i, cell in enumerate(nb.cells):
        if cell.cell_type == "code" and (cell.outputs or cell.execution_count is not None):
            print(f"{path}: cell {i} is stored with outputs (clear them before committing)", file=sys.stderr)
            return 1
    # ipykernel's debugger warns on every start that Debian's Python has frozen modules; not ours.
    os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    with tempfile.TemporaryDirectory() as folder:
        NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": folder}}).execute()
    cells = sum(1 for c in nb.cells if c.cell_type == "code")
    print(f"{path}: {cells} code cells ran")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
