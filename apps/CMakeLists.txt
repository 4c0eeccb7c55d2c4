# The product programs built on the libraries: today the handsim command.
add_subdirectory(handsim)
