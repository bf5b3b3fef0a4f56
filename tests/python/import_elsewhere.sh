#!/bin/sh
# Imported from an interpreter without numpy, the module fails with an
# ImportError that names the interpreter it is built for and the wrapper.
#   import_elsewhere.sh PYTHON_WITHOUT_NUMPY PACKAGE_PARENT BUILT_FOR
out=$(PYTHONPATH="$2" "$1" -c 'import enrich' 2>&1) && { echo "import enrich succeeded under $1" >&2; exit 1; }
echo "$out"
echo "$out" | grep -q "ImportError: enrich is built for $3 (Python [0-9.]*, with numpy); this is .* Run it through build/bin/enrich-python"
