#!/bin/sh
# Fails if the static library $1 defines a global vk* or volk* symbol (volk's function
# pointers must stay local to bspline::vulkan; see host/CMakeLists.txt).
exported=$(nm -g --defined-only "$1" | grep -E ' [A-Z] (vk|volk)[A-Za-z]')
if [ -n "$exported" ]; then
  echo "$1 exports volk symbols:"
  echo "$exported" | head -5
  exit 1
fi
echo "$1: no vk*/volk* symbol is global"
