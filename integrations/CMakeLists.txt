# Front ends in other programs, on the Python module or the executable.
add_subdirectory(blender)
