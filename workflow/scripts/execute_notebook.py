"""Execute one MyST-markdown notebook (notebooks/<name>.md) into book/generated/.

The workflow inserts one code cell at the top (tagged ``remove-cell``, so the
book does not show it) that defines ``INPUT`` — the ``results/`` files the
chapter reads, as a nested mapping by key whose leaves are paths relative to
the repository root (``get_notebook_inputs`` in workflow/rules/common.smk,
e.g. ``INPUT["per_corner"]["paper"]``) — and ``PARAMS``, the config values it
displays. The kernel runs in the repository root.
"""

from _study import redirect_stderr

redirect_stderr(snakemake.log[0])  # the kernel's stderr too

import os
import sys
import pprint
import tempfile

import jupytext
import nbformat
from nbclient import NotebookClient

nb = jupytext.read(snakemake.input.notebook)
inputs = snakemake.params.inputs


def leaves(tree):
    return [leaf for value in tree.values() for leaf in (leaves(value) if isinstance(value, dict) else [value])]


# every file the notebook is given is an input of the rule (so that a changed table re-runs it), and no other
style = snakemake.input.style  # one file or several (the book's style and its schematics)
style = [style] if isinstance(style, str) else list(style)
declared = {str(f) for f in snakemake.input} - {str(snakemake.input.notebook), *map(str, style)}
if set(leaves(inputs)) != declared:
    raise ValueError(f"INPUT of {snakemake.input.notebook} and the rule's inputs differ: "
                     f"{sorted(set(leaves(inputs)) ^ declared)}")
source = (
    "# Injected by the workflow (workflow/scripts/execute_notebook.py): the\n"
    "# results/ files this chapter reads and the config values it shows.\n"
    f"INPUT = {pprint.pformat(inputs, sort_dicts=False)}\n"
    f"PARAMS = {pprint.pformat(dict(snakemake.params.notebook), sort_dicts=True)}\n"
)
cell = nbformat.v4.new_code_cell(source)
cell.metadata["tags"] = ["remove-cell", "injected-parameters"]
nb.cells.insert(0, cell)

# The kernel must be this interpreter's (the environment the workflow runs in),
# with a private IPython directory so that no user profile changes the output.
os.environ["PATH"] = os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", "")
with tempfile.TemporaryDirectory() as ipython_dir:
    os.environ["IPYTHONDIR"] = ipython_dir
    client = NotebookClient(
        nb,
        kernel_name="python3",
        timeout=snakemake.params.timeout,
        record_timing=False,
        resources={"metadata": {"path": os.getcwd()}},
        # every cell's outputs are in by then, and no chapter has an atexit hook: the kernel is ended at once,
        # without the graceful shutdown's wait (its cost: benchmarks/README.md, CI)
        shutdown_kernel="immediate",
    )
    client.execute()

# A warning or an error printed by a cell would show in the book: refuse it here.
for index, executed in enumerate(nb.cells):
    for output in executed.get("outputs", []):
        if output.get("output_type") == "stream" and output.get("name") == "stderr":
            raise RuntimeError(f"cell {index} of {snakemake.input.notebook} wrote to stderr:\n{output['text']}")

nbformat.write(nb, snakemake.output[0])
print(f"executed {snakemake.input.notebook} -> {snakemake.output[0]}", file=sys.stderr)
