add_subdirectory(onestack)
