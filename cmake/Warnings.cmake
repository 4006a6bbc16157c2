# One place for the warning flags every target of the project gets.
function(thinobs_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
endfunction()
