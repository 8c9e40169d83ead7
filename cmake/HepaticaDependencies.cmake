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
  ITKCommon ITKIOImageBase ITKIOGDCM ITKIONIFTI ITKIONRRD ITKIOMeta ITKImageIntensity)

# Segmentation: OpenCV for contours, libmaxflow (Boykov-Kolmogorov v3) for the graph cut.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
pkg_check_modules(MAXFLOW REQUIRED IMPORTED_TARGET maxflow)
