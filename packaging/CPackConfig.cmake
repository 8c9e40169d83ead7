# Debian package: `cpack -G DEB` in the build folder (or `ninja package`).
install(FILES ${CMAKE_SOURCE_DIR}/packaging/hepatica.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${CMAKE_SOURCE_DIR}/resources/icons/hepatica.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES ${CMAKE_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} OPTIONAL)

set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "hepatica")
set(CPACK_PACKAGE_VENDOR "Hepatica developers")
set(CPACK_PACKAGE_CONTACT "Hepatica developers <hepatica@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Liver surgery planning workbench (segmentation, mapping, resection planning)")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Loaded at run time, so shlibdeps cannot see them: SVG icons, the GL driver.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libqt6svg6, libgl1-mesa-dri")
# The faster, thread-safe BLAS for CHOLMOD (docs/mapping.md, "Session 5");
# any libblas.so.3 works, so only recommended.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libopenblas0-pthread")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS
    ${CMAKE_BINARY_DIR}/lib ${CMAKE_BINARY_DIR}/lib/hepatica/modules)
include(CPack)
