# pgdvio_planes: sources are added here as the stage is built.
