# Broken on purpose: a Python object tag.
name: !!python/object/apply:os.system ['true']
