#!/usr/bin/env bash
# docs/cli.md from the command's own help: `layerlens --help` and `layerlens SUB [SUB2] --help`
# for every subcommand it lists, as Markdown. So the page cannot drift from the binary, the test
# `cli_doc_up_to_date` (tests/cli) runs this with --check and fails when the committed page differs.
#   scripts/make_cli_doc.sh build/bin/layerlens [docs/cli.md]        write the page
#   scripts/make_cli_doc.sh --check build/bin/layerlens docs/cli.md  compare (exit 1 and a diff)
set -euo pipefail
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi
exe="${1:?usage: make_cli_doc.sh [--check] LAYERLENS_EXE [OUT.md]}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${2:-$root/docs/cli.md}"

# The names listed under "Subcommands:" in a help text.
subcommands() { awk '/^Subcommands:/ {on = 1; next} on && /^  [a-z]/ {print $1} on && /^$/ {on = 0}'; }

section() {  # section "info" | "tf show" ...
  local title="layerlens${1:+ $1}"
  printf '\n## `%s`\n\n```text\n' "$title"
  # shellcheck disable=SC2086
  "$exe" $1 --help
  printf '```\n'
}

page() {
  cat <<'HEAD'
# The `layerlens` command line

This page is generated from the command's own `--help` by `scripts/make_cli_doc.sh` (rerun it
after changing an option: `scripts/make_cli_doc.sh build/bin/layerlens`); the test
`cli_doc_up_to_date` fails when it differs from what the binary prints. How the commands fit
together: the [README](../README.md); the viewer's keys and panels: [viewer.md](viewer.md).

## One vocabulary

- **Inputs.** Every command that reads a volume takes the same INPUT (one resolver,
  `scene::resolveInput`): a volume file (NIfTI, NRRD, MetaImage, RAW, InVesalius `.inv3`), a
  DICOM folder, a `layerlens mri` output folder (its `layers.nii.gz`, `layers.json` and
  `seg.nii.gz`), or `layers.nii.gz` with its `layers.json` beside it; and the same read options
  (group "Reading": `--frame`, `--raw-*`, `--dicom-series`, `--dicom-no-resample`,
  `--mem-cap-gib`). A file with several frames (4-D NIfTI) shows frame `--frame N` (default 0)
  with a note naming the count; a frame past the count exits 2.
- **Default transfer function.** Without `--tf` the input chooses: a layered volume its bands
  (`layers.json`: preset and band ranges), a CT (DICOM / `.inv3` modality CT, or values in
  Hounsfield units) `ct-head`, a T1-weighted MRI (the file name or series description says T1 /
  MPRAGE) `mri-t1`, anything else the automatic TF from the histogram. `layerlens info` prints
  the choice and why; `--tf auto` asks for the automatic TF.
- **Default view.** Anterior, zoom 1.25, in `render`, `bench` and the viewer alike.
- **`-o/--output`** is a file where one file is written (`render` of one image, `convert`,
  `gesture record`) and a folder where several are (`render --frames N`, `render --replay`:
  `frame_0000.png`, ...; `mri`, `figures`).
- **`--size WxH` or `--size N`** (N x N) everywhere a size is asked for.
- **Lens positions** (`--lens X,Y,R[,SOFT]`, also the viewer's) are pixels of the image.
- **Number lists** are comma-separated (`--lens 256,200,120`, `--phong 0.2,0.7,0.3,10`); enum
  options list their choices in the help below.
- **`--leap-url`** names the hand-tracking service (`gesture record`, the viewer).
- `render` and `bench` share one option set (lenses, sampling, `--preintegrated`, `--coarse`,
  backends): what `render` can draw, `bench` can time.

## Exit codes

| code | meaning |
|---|---|
| 0 | done |
| 1 | internal error (a bug, out of memory, a failed write) |
| 2 | bad input or usage: one line names the file or option, the field and what was expected |
| 3 | ran, but a measured target was not met (`eval`) |
HEAD
  section ""
  local s t
  for s in $("$exe" --help | subcommands); do
    section "$s"
    for t in $("$exe" "$s" --help | subcommands); do section "$s $t"; done
  done
}

tmp="$(mktemp)"
trap 'rm -f "$tmp"' EXIT
page >"$tmp"
if [ "$check" = 1 ]; then
  if ! diff -u "$out" "$tmp"; then
    echo "make_cli_doc.sh: $out differs from the binary's --help; regenerate: scripts/make_cli_doc.sh $exe" >&2
    exit 1
  fi
  exit 0
fi
mv "$tmp" "$out"
trap - EXIT
echo "wrote $out" >&2
