#!/usr/bin/env bash
# Writes the libFuzzer keyword dictionaries (-dict=) from the parsers' own
# keyword lists, so they stay in step with what the parsers know:
#   build-fuzz/ase.dict  every keyword of src/ase/keywords.h as "*NAME", plus the syntax
#   build-fuzz/x.dict    the template and header names src/x/ knows, plus the syntax
#   fuzz/make_dicts.sh OUT_DIR        (fuzz/run.sh calls it)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: fuzz/make_dicts.sh OUT_DIR}
mkdir -p "$out"
{
  grep -o 'X([A-Z0-9_]*, "[A-Z0-9_]*")' src/ase/keywords.h | sed 's/.*"\(.*\)")/"*\1"/'
  printf '%s\n' '"{"' '"}"' '"\""' '"*3DSMAX_ASCIIEXPORT\x09200"' '":"' '" A: "' '"\x09"' '"-1"' '"2147483647"' '"1e38"'
} | sort -u > "$out/ase.dict"
{
  grep -oh '"[A-Za-z][A-Za-z0-9_]*"' src/x/parser.cpp src/x/lexer.cpp | sort -u
  printf '%s\n' '"xof 0303txt 0032"' '"xof 0303bin 0032"' '"xof 0303tzip0032"' '"xof 0303bzip0032"' \
    '"{"' '"}"' '";"' '","' '"<"' '">"' '"["' '"]"' '"array"' '"DWORD"' '"FLOAT"' '"WORD"' '"STRING"' \
    '"CK"' '"\xff\xff\xff\xff"' '"0.000000"'
} | sort -u > "$out/x.dict"
echo "$out/ase.dict: $(wc -l < "$out/ase.dict") entries, $out/x.dict: $(wc -l < "$out/x.dict") entries"
