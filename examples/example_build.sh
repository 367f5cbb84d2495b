# Sourced by the examples' test.sh: an example built out of tree against
# the installed package, as a user would build it.

# example_install NATIVE_BUILD WORK: cmake --install of the build into WORK/prefix.
example_install() {
  rm -rf "$2"
  cmake --install "$1" --prefix "$2/prefix" >/dev/null
}

# example_configure SOURCE WORK NAME [cmake arguments]: configures and builds
# SOURCE into WORK/NAME against WORK/prefix.
example_configure() {
  local source=$1 work=$2 name=$3
  shift 3
  cmake -S "$source" -B "$work/$name" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" "$@" >/dev/null
  cmake --build "$work/$name" >/dev/null
}
