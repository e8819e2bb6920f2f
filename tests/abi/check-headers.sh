#!/bin/sh
# Each public header compiles on its own as C99 (-pedantic -Werror) and as C++.
# usage: check-headers.sh CC CXX (each a command line: a launcher such as ccache may lead) SRC_INCLUDE BUILD_INCLUDE HEADER...
set -eu
cc=$1; cxx=$2; srcinc=$3; buildinc=$4; shift 4
status=0
for h in "$@"; do
    name=$(basename "$h")
    for lang in c99 c11 c++11 c++17; do
        case $lang in
            c*+*) compiler=$cxx; x=c++; std="-std=$lang" ;;
            *) compiler=$cc; x=c; std="-std=$lang" ;;
        esac
        if printf '#include <gyrf/%s>\n#include <gyrf/%s>\nint gyrf_header_test_%s;\n' "$name" "$name" "$(echo "$name" | tr -c 'a-z0-9\n' _)" |
            $compiler $std -x $x -pedantic -Werror -Wall -Wextra -fsyntax-only -I"$srcinc" -I"$buildinc" - ; then
            echo "ok: $name as $lang"
        else
            echo "FAIL: $name as $lang"; status=1
        fi
    done
done
exit $status
