# cmake -DKPE=path/to/kpe -DOUTPUT=kpe-help.txt -P KpeHelpText.cmake
# Writes the --help text of kpe and of each of its subcommands, nested ones
# too (`kpe kpg eval`), into OUTPUT: the command's documentation, installed in
# share/doc/kpe. Subcommands are read from each help's "Subcommands:" list, so
# the file follows the command line without a list of its own.

# The "Subcommands:" block of a help text ends at its first empty line.
function(kpe_subcommands help out)
  set(names)
  string(FIND "${help}" "\nSubcommands:\n" at)
  if(at GREATER -1)
    string(SUBSTRING "${help}" ${at} -1 block)
    string(FIND "${block}" "\n\n" end)
    if(end GREATER -1)
      string(SUBSTRING "${block}" 0 ${end} block)
    endif()
    # "  name   description"; wrapped description lines start with more spaces.
    string(REGEX MATCHALL "\n  [a-z][a-z0-9_-]*" lines "${block}")
    foreach(line IN LISTS lines)
      string(STRIP "${line}" name)
      list(APPEND names ${name})
    endforeach()
  endif()
  set(${out} ${names} PARENT_SCOPE)
endfunction()

function(kpe_append_help words)
  execute_process(COMMAND "${KPE}" ${words} --help
                  OUTPUT_VARIABLE help ERROR_VARIABLE error RESULT_VARIABLE status)
  list(JOIN words " " joined)
  string(STRIP "kpe ${joined}" shown)
  string(APPEND shown " --help")
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${shown} failed (${status}): ${error}")
  endif()
  # Usage lines name the binary by the path it was run as.
  string(REPLACE "${KPE}" "kpe" help "${help}")
  file(APPEND "${OUTPUT}.part" "$ ${shown}\n${help}\n")
  kpe_subcommands("${help}" names)
  foreach(name IN LISTS names)
    set(subcommand ${words} ${name})
    kpe_append_help("${subcommand}")
  endforeach()
endfunction()

file(REMOVE "${OUTPUT}.part")
kpe_append_help("")
file(RENAME "${OUTPUT}.part" "${OUTPUT}")
