# pgdvio_estimator: sources are added here as the stage is built.
