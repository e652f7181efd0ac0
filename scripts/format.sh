#!/usr/bin/env bash
# The checked-in .clang-format (Google base) over the project's own C++ files
# (git ls-files '*.h' '*.cc'), with Debian's clang-format:
#   bash scripts/format.sh --check [FILE...]   lists what is not formatted; exit 1 if any
#   bash scripts/format.sh --fix [FILE...]     formats in place
#   bash scripts/format.sh --check --changed [BASE]
#                                              only the C++ files changed since BASE
#                                              (default main), committed or not
# The routine before a commit: `bash scripts/format.sh --fix --changed`.
# scripts/test.sh (CI) runs `--check` over every file.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() {
  sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

mode="${1:-}"
case "$mode" in
  --check | --fix) shift ;;
  *) usage ;;
esac

format="${CLANG_FORMAT:-clang-format}"
if ! command -v "$format" > /dev/null; then
  echo "format.sh: $format not found (Debian package clang-format; scripts/setup.sh installs it)" >&2
  exit 2
fi

files=()
if [ "${1:-}" = "--changed" ]; then
  base="${2:-main}"
  if ! git rev-parse --verify --quiet "$base" > /dev/null; then
    echo "format.sh: --changed: no such revision '$base'" >&2
    exit 2
  fi
  while IFS= read -r f; do
    [ -f "$f" ] && files+=("$f")
  done < <( (git diff --name-only --diff-filter=d "$(git merge-base "$base" HEAD)" -- '*.h' '*.cc'
             git ls-files --others --exclude-standard -- '*.h' '*.cc') | sort -u)
elif [ $# -gt 0 ]; then
  files=("$@")
else
  while IFS= read -r f; do files+=("$f"); done < <(git ls-files -- '*.h' '*.cc')
fi
if [ ${#files[@]} -eq 0 ]; then
  echo "format.sh: no C++ files to look at" >&2
  exit 0
fi

if [ "$mode" = "--fix" ]; then
  "$format" --style=file -i "${files[@]}"
  echo "format.sh: formatted ${#files[@]} file(s)" >&2
  exit 0
fi

unformatted=()
for f in "${files[@]}"; do
  if ! "$format" --style=file --dry-run --Werror "$f" > /dev/null 2>&1; then
    unformatted+=("$f")
  fi
done
if [ ${#unformatted[@]} -gt 0 ]; then
  printf '%s\n' "${unformatted[@]}"
  echo "format.sh: ${#unformatted[@]} of ${#files[@]} file(s) not formatted as .clang-format says" \
       "(bash scripts/format.sh --fix FILE... formats them)" >&2
  exit 1
fi
echo "format.sh: ${#files[@]} file(s) formatted as .clang-format says" >&2
