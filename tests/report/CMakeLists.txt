# Tests of src/report land with the part.
