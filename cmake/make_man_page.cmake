# cmake -DHELP2MAN=... -DEXE=.../layerlens -DVERSION=x.y.z -DOUT=.../layerlens.1 -P make_man_page.cmake
# writes OUT and OUT.gz.
# The man page is help2man's rendering of `layerlens --help`, with a COMMANDS section holding
# every subcommand's --help (so the page cannot drift from the program), plus FILES and
# ENVIRONMENT, which --help does not print.
foreach(v HELP2MAN EXE VERSION OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "make_man_page.cmake: -D${v}=... is required")
  endif()
endforeach()

function(run_help out_var)
  execute_process(COMMAND ${EXE} ${ARGN} --help OUTPUT_VARIABLE text ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "make_man_page.cmake: `${EXE} ${ARGN} --help` failed (${rc}): ${err}")
  endif()
  set(${out_var} "${text}" PARENT_SCOPE)
endfunction()

# roff: a backslash is \e; a line starting with '.' or '\'' would be a request: \& before it.
function(roff_escape out_var text)
  string(REPLACE "\\" "\\e" text "${text}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" text "${text}")
  set(${out_var} "${text}" PARENT_SCOPE)
endfunction()

# Subcommand names: the first word of each indented line under CLI11's "Subcommands:" heading.
function(subcommands_of out_var text)
  string(REPLACE ";" "\\;" lines "${text}")
  string(REPLACE "\n" ";" lines "${lines}")
  set(in_subcommands OFF)
  set(names "")
  foreach(line IN LISTS lines)
    if(line MATCHES "^[A-Za-z][A-Za-z ]*:[ ]*$")
      string(TOUPPER "${line}" heading)
      if(heading MATCHES "^SUBCOMMANDS")
        set(in_subcommands ON)
      else()
        set(in_subcommands OFF)
      endif()
    elseif(in_subcommands AND line MATCHES "^[ ]+([A-Za-z0-9][A-Za-z0-9_-]*)")
      list(APPEND names ${CMAKE_MATCH_1})
    endif()
  endforeach()
  set(${out_var} "${names}" PARENT_SCOPE)
endfunction()

run_help(top)
subcommands_of(subcommands "${top}")

get_filename_component(outdir "${OUT}" DIRECTORY)
file(MAKE_DIRECTORY "${outdir}")
set(include_file "${OUT}.h2m")
set(text "[COMMANDS]\nEach command's own \\fB--help\\fR:\n")
# Each command, then its own subcommands (tf list, gesture replay, ...), one level down.
set(n 0)
foreach(cmd IN LISTS subcommands)
  run_help(help ${cmd})
  subcommands_of(inner "${help}")
  set(pages "${cmd}")
  foreach(sub IN LISTS inner)
    list(APPEND pages "${cmd} ${sub}")
  endforeach()
  foreach(page IN LISTS pages)
    if(NOT page STREQUAL cmd)
      string(REPLACE " " ";" words "${page}")
      run_help(help ${words})
    endif()
    # Usage lines name the program as it was called: the build tree's path.
    string(REPLACE "${EXE}" "layerlens" help "${help}")
    roff_escape(help "${help}")
    string(APPEND text ".SS \"layerlens ${page}\"\n.nf\n${help}\n.fi\n")
    math(EXPR n "${n} + 1")
  endforeach()
endforeach()
string(APPEND text [=[
[FILES]
.TP
.I <prefix>/share/layerlens/presets/*.json
The transfer function presets (\fB--tf ct-head\fR, \fBmri-t1\fR, \fBmri-layers\fR), found
relative to the executable: \fI<bin>/../share/layerlens/presets\fR.
[ENVIRONMENT]
.TP
.B LAYERLENS_PRESETS
A ':'-separated list of folders searched for presets before the installed ones.
[SEE ALSO]
\fBlayerlens view \-\-help\fR for the desktop viewer \fBlayerlens-viewer\fR, installed beside
\fBlayerlens\fR where it was built.
]=])
file(WRITE "${include_file}" "${text}")

execute_process(COMMAND ${HELP2MAN} --no-info --no-discard-stderr --section=1
                        "--name=inspect the tissue layers of head CT and brain MRI"
                        "--version-string=${VERSION}" "--include=${include_file}"
                        "--output=${OUT}.tmp" ${EXE}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "make_man_page.cmake: help2man failed (${rc}): ${err}")
endif()
file(RENAME "${OUT}.tmp" "${OUT}")
# Installed compressed, as Debian's policy asks (man reads both): layerlens.1.gz beside it.
get_filename_component(name "${OUT}" NAME)
file(ARCHIVE_CREATE OUTPUT "${OUT}.gz.tmp" PATHS "${OUT}" FORMAT raw COMPRESSION GZip COMPRESSION_LEVEL 9)
file(RENAME "${OUT}.gz.tmp" "${OUT}.gz")
message(STATUS "layerlens.1: ${n} command pages")
