# Strict warnings for every first-party target. The core must stay clean under
# -Wconversion and -Wdouble-promotion because AVR double is 32-bit and int is 16-bit.
function(megarover_strict_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wconversion -Wdouble-promotion -Wshadow -Werror)
endfunction()
