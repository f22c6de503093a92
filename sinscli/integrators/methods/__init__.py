"""The integration methods, one module per family, each registering its methods.

One module per family of integration methods; each registers its methods with
:func:`sinscli.integrators.registry.register` when imported. The registry imports every
module found here (:func:`~sinscli.integrators.registry.load_methods`): a new method or
family is one new file.
"""

#: families listed first, in this order (the rest follow in name order)
FIRST = ("poisson", "bortz", "quaternion")
