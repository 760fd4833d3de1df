# `cmake --install` into a fresh prefix outside the build tree, then the installed binary,
# run from another folder and after the prefix is moved, finds its data (install_test.cmake).
add_test(NAME install_relocatable
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DCMAKE_INSTALL_BINDIR=${CMAKE_INSTALL_BINDIR}
                 -DCMAKE_INSTALL_DATADIR=${CMAKE_INSTALL_DATADIR}
                 -DCMAKE_INSTALL_DOCDIR=${CMAKE_INSTALL_DOCDIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install_relocatable PROPERTIES TIMEOUT 300)
