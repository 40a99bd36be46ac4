# pgdvio_points: sources are added here as the stage is built.
