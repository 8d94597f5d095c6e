#!/usr/bin/env bash
# The installed package as a user meets it: `cmake --install` into a fresh prefix; every
# installed header compiles alone; examples/consumer (C++, GoogleTest) and examples/fortran
# (iso_c_binding) are copied out of the tree and built against the prefix alone, and run; the
# prefix, moved elsewhere, still finds its data (relocatable). Usage: install_test.sh BUILD SRC
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
prefix="$tmp/prefix"
echo "installed: $(find "$prefix" -type f | wc -l) files"
# Every public header alone (its own includes, nothing before it).
find "$prefix/include" -name '*.hpp' -o -name '*.h' | sort > "$tmp/headers"
flags=(-std=c++20 -fsyntax-only -fopenmp -I"$prefix/include" -I/usr/include/eigen3
  -I/usr/include/hdf5/serial)
failed=0
while read -r h; do
  rel=${h#"$prefix/include/"}
  if ! echo "#include \"$rel\"" | c++ "${flags[@]}" -x c++ - 2> "$tmp/header.err"; then
    echo "header $rel does not compile alone:" >&2
    head -5 "$tmp/header.err" >&2
    failed=1
  fi
done < "$tmp/headers"
[ "$failed" = 0 ] || exit 1
echo "headers: $(wc -l < "$tmp/headers") compile alone"
# The examples, outside the source tree, against the prefix only.
cp -r "$src/examples/consumer" "$src/examples/fortran" "$tmp/"
for example in consumer fortran; do
  cmake -S "$tmp/$example" -B "$tmp/$example/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$prefix" > "$tmp/$example.configure.log" ||
    { cat "$tmp/$example.configure.log" >&2; exit 1; }
  cmake --build "$tmp/$example/build" > "$tmp/$example.build.log" ||
    { tail -30 "$tmp/$example.build.log" >&2; exit 1; }
done
ctest --test-dir "$tmp/consumer/build" --output-on-failure
"$tmp/fortran/build/check_dustywave"
# Relocatable: the moved prefix's command names its own data.
mv "$prefix" "$tmp/moved"
data=$("$tmp/moved/bin/multigrain" --version | sed -n 's/^data //p')
[ "$data" = "$tmp/moved/share/multigrain" ] ||
  { echo "moved prefix: --version says data '$data', not $tmp/moved/share/multigrain" >&2; exit 1; }
echo "relocated: data found at the moved prefix"
