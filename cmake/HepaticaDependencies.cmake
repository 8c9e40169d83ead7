# Every third-party dependency, found once for the whole tree.
find_package(Threads REQUIRED)
find_package(OpenMP)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)

# Only VTK modules without Qt: Debian's VTK Qt support is built against Qt5.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonComputationalGeometry CommonDataModel CommonExecutionModel CommonMath CommonTransforms
  FiltersCore FiltersGeneral FiltersGeometry FiltersModeling FiltersSources FiltersExtraction
  ImagingCore ImagingGeneral ImagingMath ImagingStencil ImagingMorphological ImagingSources
  IOCore IOLegacy IOXML IOGeometry IOPLY IOImage
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation RenderingLabel
  RenderingImage InteractionStyle InteractionWidgets)

# Only the ITK modules the image readers need (ITK_USE_FILE would link FFTW too).
find_package(ITK 5.2 REQUIRED COMPONENTS
  ITKCommon ITKIOImageBase ITKIOGDCM ITKIONIFTI ITKIONRRD ITKIOMeta ITKImageIntensity
  ITKRegionGrowing) # ConfidenceConnectedImageFilter: the region-growing baseline (docs/segmentation.md)

# Segmentation: OpenCV for contours (plots: PNG encoding), libmaxflow (Boykov-Kolmogorov v3) for the graph cut.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
pkg_check_modules(MAXFLOW REQUIRED IMPORTED_TARGET maxflow)

# Surface preparation (src/core/mesh/CgalMeshOps.cpp only): CGAL 5.5's
# header-only Polygon_mesh_processing (GPL-3, as the project), with Eigen 3
# for the sparse solves of hole fairing.
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(CGAL_Eigen3_support)

# Spherical mapping (src/core/mapping): Eigen 3 and SuiteSparse CHOLMOD for
# the sparse Cholesky solves (Debian libsuitesparse-dev). Mapping engineer.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
if(NOT TARGET Hepatica::CHOLMOD)
  add_library(Hepatica::CHOLMOD INTERFACE IMPORTED)
  set_target_properties(Hepatica::CHOLMOD PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${CHOLMOD_LIBRARY}")
endif()
