# Coordinate reference systems and georeferencing.
adit_component(geo PUBLIC_LIBS adit_io Eigen3::Eigen PRIVATE_LIBS GeographicLib::GeographicLib)
