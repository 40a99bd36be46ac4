# pgdvio_drift: sources are added here as the stage is built.
