# Bash completion of bridgemc: its commands, a command's options and the files they take.
# Installed to share/bash-completion/completions/bridgemc (cmake --install); or source it.
# The commands and options are read from the program's own help (`bridgemc --help`, `bridgemc
# CMD --help`, `bridgemc study SUB --help`) when completing, so they are this build's and cannot
# drift from it.
_bridgemc() {
  local cur prev program
  cur=${COMP_WORDS[COMP_CWORD]}
  prev=${COMP_WORDS[COMP_CWORD-1]}
  program=${COMP_WORDS[0]}
  local command=${COMP_WORDS[1]}
  if [ "$COMP_CWORD" -eq 1 ]; then
    # The commands: the indented first words of the help's "commands:" block, and --version.
    local commands
    commands=$("$program" --help 2>/dev/null | sed -n '/^commands:/,/^$/p' |
      sed -n 's/^  \([a-z][a-z]*\).*/\1/p')
    COMPREPLY=($(compgen -W "$commands --help --version" -- "$cur"))
    return
  fi
  local help_of=("$command")
  if [ "$command" = study ]; then
    if [ "$COMP_CWORD" -eq 2 ]; then
      local subcommands
      subcommands=$("$program" study --help 2>/dev/null | sed -n 's/^  bridgemc study \([a-z]*\).*/\1/p')
      COMPREPLY=($(compgen -W "$subcommands" -- "$cur"))
      return
    fi
    help_of=(study "${COMP_WORDS[2]}")
  fi
  case "$prev" in
    --db|--history|--phases|--config|--out) COMPREPLY=($(compgen -f -- "$cur")); return ;;
  esac
  if [[ "$cur" == -* ]]; then
    local options
    options=$("$program" "${help_of[@]}" --help 2>/dev/null | grep -o -- '--[a-z0-9][a-z0-9-]*' |
      sort -u)
    COMPREPLY=($(compgen -W "$options" -- "$cur"))
    return
  fi
  # A positional argument: a case's or a study's JSON file (or a directory on the way to it).
  COMPREPLY=($(compgen -f -X '!*.json' -- "$cur") $(compgen -d -- "$cur"))
}
complete -o filenames -F _bridgemc bridgemc
